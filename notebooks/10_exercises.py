# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 10 · Exercises with feedback
#
# **What this teaches.** Writing the core of Algorithm 1 yourself: the motion Jacobians (steps 3-4), the
# measurement Jacobian (step 11) and one incremental update (steps 8-15). Each check from
# `ekfteach.lecture.exercises` calls your function at a handful of poses (headings near $\pm\pi$, a landmark
# straight behind) and tells you right or wrong, and where: which matrix, which row, at which pose.
#
# Write each function in its cell and run the check below it. In this (instructor's) edition each function
# cell holds a worked solution, collapsed: expand it only after trying. The student edition
# (`python -m ekfteach student-edition`) replaces each body by `raise NotImplementedError`. The package's own
# versions are `ekfteach.core.models.motion_jacobians`, `ekfteach.core.models.measurement_jacobian` and
# `ekfteach.lecture.exercises.reference_incremental_update`.
#
# Needs from before: steps 3-4 ([notebook 01](01_prediction.ipynb)), step 11 ([notebook 02](02_measurement.ipynb))
# and steps 8-15 ([notebook 03](03_incremental_update.ipynb)).

# %%
import numpy as np

from ekfteach.lecture.errata import box_jacobian
from ekfteach.lecture.exercises import check_incremental_update, check_measurement_jacobian, check_motion_jacobians

# %% [markdown]
# ## What feedback looks like
# The handout's algorithm box prints step 11 with other signs. Checked as if it were a student's answer:

# %%
print(check_measurement_jacobian(box_jacobian))

# %% [markdown]
# ## Exercise 1: F and G (steps 3-4)
# `mu = [x, y, theta]`, `u = [T, phi]`; the robot turns by phi, then drives T. Return `(F, G)`, shapes (3, 3)
# and (3, 2).

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
def my_motion_jacobians(mu, u):
    """Steps 3-4: return (F, G) at pose mu = [x, y, theta] and control u = [T, phi]."""
    x, y, theta = mu
    T, phi = u
    c, s = np.cos(theta + phi), np.sin(theta + phi)
    F = np.array([[1.0, 0.0, -T * s], [0.0, 1.0, T * c], [0.0, 0.0, 1.0]])
    G = np.array([[c, -T * s], [s, T * c], [0.0, 1.0]])
    return F, G


# %%
print(check_motion_jacobians(my_motion_jacobians))

# %% [markdown]
# ## Exercise 2: H (step 11)
# `delta = landmark - [x, y]`, `q = delta @ delta`; the reading is `[sqrt(q), atan2(delta_y, delta_x) - theta]`.
# Return H, shape (2, 3).

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
def my_measurement_jacobian(mu, landmark):
    """Step 11: return H (2x3) of the reading of landmark [m_x, m_y] from pose mu."""
    dx, dy = landmark[0] - mu[0], landmark[1] - mu[1]
    q = dx * dx + dy * dy
    sq = np.sqrt(q)
    return np.array([[-dx / sq, -dy / sq, 0.0], [dy / q, -dx / q, -1.0]])


# %%
print(check_measurement_jacobian(my_measurement_jacobian))

# %% [markdown]
# ## Exercise 3: one incremental update (steps 8-15)
# Given the current `mu`, `Sigma`, one reading `z_i = [r, psi]` of `landmark` and the measurement
# covariance `Q`, return the updated `(mu, Sigma)`. Mind step 12's sign, and wrap the bearing innovation
# (the last test case has a landmark straight behind the robot).

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
def my_incremental_update(mu, Sigma, z_i, landmark, Q):
    """Steps 8-15 for one reading z_i = [r, psi] of landmark: return the updated (mu, Sigma)."""
    dx, dy = landmark[0] - mu[0], landmark[1] - mu[1]
    q = dx * dx + dy * dy
    z_hat = np.array([np.sqrt(q), np.arctan2(dy, dx) - mu[2]])
    H = my_measurement_jacobian(mu, landmark)
    S = H @ Sigma @ H.T + Q  # step 12 with + Q
    K = Sigma @ H.T @ np.linalg.inv(S)
    y = z_i - z_hat
    y[1] = (y[1] + np.pi) % (2 * np.pi) - np.pi  # wrap the bearing innovation
    mu_new = mu + K @ y
    mu_new[2] = (mu_new[2] + np.pi) % (2 * np.pi) - np.pi
    return mu_new, (np.eye(3) - K @ H) @ Sigma


# %%
print(check_incremental_update(my_incremental_update))

# %% [markdown]
# ## Exercises
# Answers are hidden under **Answer**: try first.
#
# 1. Make all three checks print "right". Then break one sign on purpose (say, $F_{23} = -T\cos(\theta + \phi)$):
#    does the message point at it?
#
#    <details><summary>Answer</summary>
#
#    Yes: it names the matrix, the row and the test pose, e.g. `row 2 of F is wrong at mu = [0  0  0], u = [1  0]:
#    expected [0  1  1], got [0  1  -1]`.
#    </details>
#
# 2. In exercise 3, forget to wrap the bearing innovation. Which test case catches it, and why that one?
#
#    <details><summary>Answer</summary>
#
#    The case with the landmark at (-5, -0.02), straight behind the robot: `element 1 of mu is wrong at
#    mu = [0  0  0], landmark [-5  -0.02]`. Its reading and prediction fall on either side of $\pm\pi$, so the
#    unwrapped innovation is about $2\pi$ off; in the cases before it both bearings are on the same side and the
#    wrap changes nothing.
#    </details>
#
# 3. Use `H S H^T - Q` in step 12, as the handout's box prints it. What does the check say?
#
#    <details><summary>Answer</summary>
#
#    It fails at the first test case: `element 1 of mu is wrong at mu = [0  0  0], landmark [5  5]: expected
#    0.02112, got 0.03348`. With "- Q" the innovation covariance is too small, the gain too large, and the update
#    over-corrects (notebook [06](06_errata.ipynb), the box's step 12).
#    </details>
