"""ekfteach: the handout's EKF localization (Algorithm 1) on filterpy, for teaching."""
from .filter import LectureEKF, bearing_residual
from .models import measure, measurement_jacobian, motion, motion_jacobians, wrap_angle
from .particle import LecturePF
from .ukf import LectureUKF

__all__ = [
    "LectureEKF",
    "LecturePF",
    "LectureUKF",
    "bearing_residual",
    "measure",
    "measurement_jacobian",
    "motion",
    "motion_jacobians",
    "wrap_angle",
]
