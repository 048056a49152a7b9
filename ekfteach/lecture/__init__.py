"""The lecture's content: the handout's printed numbers, the worked example computed, the
handout's mistakes reproduced, and the exercise checks."""
