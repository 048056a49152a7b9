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
# `ekfteach.exercises` calls your function at a handful of poses (headings near $\pm\pi$, a landmark
# straight behind) and tells you right or wrong, and where: which matrix, which row, at which pose.
#
# Replace each `raise NotImplementedError` with your code and re-run the cell. The reference solutions are
# `ekfteach.models.motion_jacobians`, `ekfteach.models.measurement_jacobian` and
# `ekfteach.exercises.reference_incremental_update`: try first, look after.

# %%
import numpy as np

from ekfteach.errata import box_jacobian
from ekfteach.exercises import check_incremental_update, check_measurement_jacobian, check_motion_jacobians

# %% [markdown]
# ## What feedback looks like
# The handout's algorithm box prints step 11 with other signs. Checked as if it were a student's answer:

# %%
print(check_measurement_jacobian(box_jacobian))

# %% [markdown]
# ## Exercise 1: F and G (steps 3-4)
# `mu = [x, y, theta]`, `u = [T, phi]`; the robot turns by phi, then drives T. Return `(F, G)`, shapes (3, 3)
# and (3, 2).

# %%
def my_motion_jacobians(mu, u):
    x, y, theta = mu
    T, phi = u
    raise NotImplementedError("write F and G here")


print(check_motion_jacobians(my_motion_jacobians))

# %% [markdown]
# ## Exercise 2: H (step 11)
# `delta = landmark - [x, y]`, `q = delta @ delta`; the reading is `[sqrt(q), atan2(delta_y, delta_x) - theta]`.
# Return H, shape (2, 3).

# %%
def my_measurement_jacobian(mu, landmark):
    raise NotImplementedError("write H here")


print(check_measurement_jacobian(my_measurement_jacobian))

# %% [markdown]
# ## Exercise 3: one incremental update (steps 8-15)
# Given the current `mu`, `Sigma`, one reading `z_i = [r, psi]` of `landmark` and the measurement
# covariance `Q`, return the updated `(mu, Sigma)`. Mind step 12's sign, and wrap the bearing innovation
# (the last test case has a landmark straight behind the robot).

# %%
def my_incremental_update(mu, Sigma, z_i, landmark, Q):
    raise NotImplementedError("write steps 8-15 here")


print(check_incremental_update(my_incremental_update))

# %% [markdown]
# ## Exercises
# 1. Make all three checks print "right". Then break one sign on purpose: does the message point at it?
# 2. In exercise 3, forget to wrap the bearing innovation. Which test case catches it, and why only that one?
# 3. Use `H S H^T - Q` in step 12, as the handout's box prints it. What does the check say?
