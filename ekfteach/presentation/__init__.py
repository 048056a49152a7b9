"""Presentation: numbers as a student reads them, the example as text, Markdown, LaTeX or JSON,
confidence ellipses and one function per figure."""
