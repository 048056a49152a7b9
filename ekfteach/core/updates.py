"""What the UKF and the particle filter share with LectureEKF's interface: checked readings, undone refusals.

:class:`LandmarkUpdates` gives a filter ``update_landmark`` and ``update_batch`` (the interface of
:class:`ekfteach.core.filter.LectureEKF`) on top of its own ``_update(z, landmarks)``; every argument is
checked before the state is touched, and :func:`snapshot` / :func:`restore` put the state back when
an update fails halfway.
"""
import numpy as np

from ekfteach.core.validation import as_array, as_landmark, as_reading


def check_batch(z, landmarks, mu):
    """Validate readings ``(N, 2)`` and their landmarks ``(N, 2)`` against the pose ``mu``."""
    z = as_array(z, "z", (None, 2))
    landmarks = as_array(landmarks, "landmarks", (None, 2))
    if len(z) != len(landmarks):
        raise ValueError(f"z has {len(z)} readings but landmarks has {len(landmarks)} landmarks")
    if len(z) == 0:
        raise ValueError("z must hold at least one reading")
    for i, (z_i, m) in enumerate(zip(z, landmarks)):
        as_reading(z_i, f"z[{i}]")
        as_landmark(m, f"landmarks[{i}]", mu)
    return z, landmarks


def snapshot(obj):
    """A copy of ``obj``'s attributes (arrays copied) for :func:`restore`: a refused call changes nothing."""
    return {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in vars(obj).items()}


def restore(obj, saved):
    """Put back the attributes :func:`snapshot` saved, and drop any added since."""
    vars(obj).clear()
    vars(obj).update(saved)


class LandmarkUpdates:
    """``update_landmark`` and ``update_batch`` for a filter with ``mu`` and ``_update(z, landmarks)``."""

    def update_landmark(self, z_i, landmark):
        """Steps 8-15 for one reading (incremental mode), at the current estimate.

        Parameters
        ----------
        z_i : array_like, shape (2,)
            Reading ``[r, psi]`` of ``landmark``, bearing in the atan2 convention.
        landmark : array_like, shape (2,)
            Landmark position ``[m_x, m_y]``.
        """
        z = as_reading(z_i, "z_i")
        m = as_landmark(landmark, "landmark", self.mu)
        self._update(z[None, :], m[None, :])

    def update_batch(self, z, landmarks):
        """Steps 8-15 for all readings at once (batch mode).

        Parameters
        ----------
        z : array_like, shape (N, 2)
            Readings ``[r, psi]``, one row per landmark.
        landmarks : array_like, shape (N, 2)
            Landmark positions, in the same order as ``z``.
        """
        z, landmarks = check_batch(z, landmarks, self.mu)
        self._update(z, landmarks)
