"""ekfteach: the handout's EKF localization (Algorithm 1) on filterpy, for teaching."""
import importlib

# Loaded on first use: ``python -m ekfteach --help`` must not pay for filterpy (and the scipy and
# matplotlib it imports) before it prints anything.
_WHERE = {
    "LectureEKF": "core.filter",
    "LecturePF": "core.particle",
    "LectureUKF": "core.ukf",
    "bearing_residual": "core.filter",
    "measure": "core.models",
    "measurement_jacobian": "core.models",
    "motion": "core.models",
    "motion_jacobians": "core.models",
    "wrap_angle": "core.models",
}

__all__ = list(_WHERE)


def __getattr__(name):
    if name in _WHERE:
        value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
