"""Tools: the command line, the course website, grading hand-worked answers, the student edition."""
