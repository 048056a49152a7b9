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
# # 06 · Errata: the handout's numbers, reproduced and corrected
#
# **What this teaches.** How to audit a worked example. The handout's algorithm box and its printed numbers
# disagree with each other and with the textbook EKF. For each mistake (M1-M8 of
# [the errata](../docs/errata.md), and the box's own), one section: what the handout prints (exactly as
# printed), the correct value (the project's reference case), the mistaken computation run step by step
# here, which reproduces the printed digits, and the verdict. Nothing is typed in as a result; the printed
# numbers live in `ekfteach.lecture.handout` and are only compared against.
#
# Verdicts compare at the printed precision: *agrees* (rounds to the printed digits), *agrees to the last
# digit* (off by one unit of the last digit: truncated, or computed from rounded inputs), *differs*.
# Computed values are shown with two significant digits more than the printed ones.
#
# Needs from before: notebooks [01](01_prediction.ipynb) to [04](04_batch_update.ipynb), whose correct
# computations are the "correct" lines here.

# %%
import numpy as np

from ekfteach.lecture import handout
from ekfteach.lecture.errata import (audit, box_jacobian, five_block_update, jacobian_with_q, leftover_landmark1_update,
                             literal_box_update, measure_atan, verdict)
from ekfteach.lecture.example import MEASUREMENT_COV, worked_example
from ekfteach.lecture.exercises import check_answer
from ekfteach.core.filter import LectureEKF, bearing_residual
from ekfteach.presentation.formatting import fmt, show
from ekfteach.core.models import measure, measurement_jacobian, motion
from ekfteach.lecture.printed import show_computed, show_printed

P, L = handout.PRINTED, handout.LANDMARKS
ex = worked_example()
for r in audit():
    tag = f"[{r['mistake']}] " if r["mistake"] else ""
    print(f"{r['what']:22s} {tag}printed vs correct: {r['verdict_correct']}"
          + (f"; printed vs mistaken computation: {r['verdict_reproduced']}" if r["reproduced"] is not None else ""))

# %% [markdown]
# The table is the summary; the sections below show each line. Inputs the handout prints correctly (and
# that are used below as printed): $\mu_0 = 0$, $\Sigma_0 = 0$, $u_1 = [1, 0]$, $R = \mathrm{diag}(0.01, 0.01)$, the
# landmarks, and:

# %%
for key, what, value in [("mu_pred", "mu_hat, step 2", ex["mu_pred"]), ("F", "F, step 3", ex["F"]),
                         ("G", "G, step 4", ex["G"]), ("Sigma_pred", "Sigma_hat, step 5", ex["Sigma_pred"])]:
    show_printed(f"printed {what}", key)
    show_computed(f"correct {what}", key, value, note=verdict(key, value))

# %% [markdown]
# ## m1 the control noise typo
# **Printed:** $c = [0.017, -0.013]$ and $u_{actual} = u_1 + c = [1.017, -0.103]$, and a true pose.
# **Mistaken computation:** $u_1 + c$ with the printed $c$ is not the printed $u_{actual}$. The printed true
# pose needs a heading noise of about $-0.1028$, close to $-0.103$: so $u_{actual}$ is right and the typo
# is in $c$. **Correct:** $c = u_{actual} - u_1 = [0.017, -0.103]$.

# %%
show_printed("printed c       ", "c")
show_printed("printed u_actual", "u_actual")
show("u_1 + printed c ", handout.U1 + P["c"], 4, note=verdict("u_actual", handout.U1 + P["c"]) + " with printed u_actual")
show_computed("correct c = u_actual - u_1", "c", ex["c"], note=verdict("c", ex["c"]) + " with printed c")
show_printed("printed true pose", "true_pose")
show_computed("true pose from u_actual", "true_pose", motion(handout.MU0, P["u_actual"]),
              note=verdict("true_pose", motion(handout.MU0, P["u_actual"])))
show("heading noise the printed pose needs", P["true_pose"][2] - handout.U1[1], 4)

# %% [markdown]
# **Verdict:** the printed $c$ is a typo (M1); the printed true pose was rounded from an unprinted control
# noise of about $-0.1028$. The reference case uses $u_{actual}$ as printed, whose true pose differs from the
# printed one in the last digits.

# %% [markdown]
# ## m2 atan instead of atan2
# **Printed:** the noise-free readings $z$ from the true pose. **Mistaken computation:** step 10 with
# $\arctan(\delta_y/\delta_x)$ from the printed true pose, landmark by landmark. **Correct:** $\mathrm{atan2}$,
# which differs by $\pi$ for landmarks 2 and 3 ($\delta_x < 0$: behind the robot).

# %%
pose = P["true_pose"]
for i, m in enumerate(L, 1):
    dx, dy = m - pose[:2]
    print(f"landmark {i}: delta = {fmt([dx, dy], 5)}, atan(dy/dx) - theta = {np.arctan(dy / dx) - pose[2]:7.4f}, "
          f"atan2(dy, dx) - theta = {np.arctan2(dy, dx) - pose[2]:7.4f}")
z_atan = np.array([measure_atan(pose, m) for m in L])
show_printed("printed z      ", "z_true")
show_computed("atan  (mistake)", "z_true", z_atan, note=verdict("z_true", z_atan))
show_computed("atan2 (correct)", "z_true", ex["z_true"], note=verdict("z_true", ex["z_true"]) + "; from the reference true pose")

# %% [markdown]
# The printed noisy $z$ and $\hat z$ use the same atan convention, so in the handout the $\pi$ errors cancel in
# the innovation. Fed unconverted into a correct (atan2) filter, those readings look half a turn away from
# where it expects landmarks 2 and 3, and drag $y$ and $\theta$ far off. The reference case adds $\pi$ to
# those two bearings (`ekfteach.lecture.example.to_atan2_convention`).

# %%
ekf = LectureEKF(ex["mu0"], ex["Sigma0"], ex["R"], ex["Q"])
ekf.predict(ex["u"])
ekf.update_batch(P["z_noisy"], L)
show("mu from the printed readings, unconverted", ekf.mu, 4)
show("mu from the converted readings (correct) ", ex["batch"]["mu"], 4)

# %% [markdown]
# **Verdict:** the printed readings are atan bearings (M2): every printed noise-free $z$ is reproduced.

# %% [markdown]
# ## m3 arrays one block too long
# **Printed:** $\hat z$, $H^1..H^4$ and the 3x8 batch $K$. They look odd: $\hat z$ has landmarks 1 and 4 twice and
# $H^3 = H^4$. **Mistaken computation:** the update that produced them stacked *five* 2-row blocks
# (`ekfteach.lecture.errata.five_block_update`): $H$ and $\hat z$ for landmarks 1, 2, 3, 4, 4, and the readings
# $n_1, z^1, z^2, z^3, z^4$, so each reading is paired with the next landmark's prediction ($n_1$ is a
# noise-sized value, not a reading; 0 here). It also uses atan (M2) and one stale $q$ (M4). Block by block,
# from the printed inputs:

# %%
five = five_block_update(P["mu_pred"], P["Sigma_pred"], P["z_noisy"], L, MEASUREMENT_COV)
order = [1, 2, 3, 4, 4]
for b in range(5):
    reading = "n1 (not a reading)" if b == 0 else f"z^{b}"
    print(f"block {b + 1}: H and z_hat of landmark {order[b]}, paired with {reading} = {fmt(five['z'][2 * b:2 * b + 2], 3)}")
    show(f"  z_hat block {b + 1}", five["z_hat"][2 * b:2 * b + 2], 3)
    show(f"  H block {b + 1}    ", five["H"][2 * b:2 * b + 2], 3)

# %% [markdown]
# The printed $\hat z$ and $H^1..H^4$ are blocks 2 to 5, and the printed $K$ is columns 3 to 10 of the 3x10 gain:

# %%
show_printed("printed z_hat       ", "z_hat")
show_computed("z_hat blocks 2 to 5 ", "z_hat", five["z_hat"][2:], note=verdict("z_hat", five["z_hat"][2:].reshape(4, 2)))
show_computed("correct z_hat       ", "z_hat", ex["z_hat"], note=verdict("z_hat", ex["z_hat"]))
for i in range(4):
    show_printed(f"printed H^{i + 1}", "H", block=i)
    show_computed(f"H block {i + 2} ", "H", five["H"][2 * i + 2:2 * i + 4])
print("printed H^1..H^4 against blocks 2 to 5:", verdict("H", five["H"][2:].reshape(4, 2, 3)),
      "| against the correct H:", verdict("H", ex["H"]))
show("K, 3x10 gain of the five blocks", five["K"], 3)
show_printed("printed K", "K_batch")
show_computed("K columns 3 to 10", "K_batch", five["K"][:, 2:], note=verdict("K_batch", five["K"][:, 2:]))
show_computed("correct K", "K_batch", ex["batch"]["K"], note=verdict("K_batch", ex["batch"]["K"]))

# %% [markdown]
# **Verdict:** the arrays were one block too long (M3). Two of the 16 distinct $K$ values print with a last
# digit off by one (0.1085 as 0.10, -0.1061 as -0.10; see M6), hence "agrees to the last digit".

# %% [markdown]
# ## m4 a stale q
# **Printed:** $H^1$ and $H^2$ (blocks 2 and 3: landmarks 2 and 3). **Mistaken computation:** step 11 with
# $q = 41$, the $q$ of landmark 1, for every block; landmarks 2 and 3 are farther: $q = 61$. **Correct:**
# each landmark's own $q$ (at the same, five-block, pairing).

# %%
for i in (1, 2):
    q_own = float(np.sum((L[i] - P["mu_pred"][:2]) ** 2))
    print(f"landmark {i + 1}: its own q = {q_own:g}, the stale q = 41")
    show(f"  H with q = 41 (mistake)", jacobian_with_q(P["mu_pred"], L[i], 41.0), 4)
    show(f"  H with q = {q_own:g} (own q)", measurement_jacobian(P["mu_pred"], L[i]), 4)
fresh = np.array([measurement_jacobian(P["mu_pred"], L[i]) for i in (1, 2, 3, 3)])
stale = np.array([jacobian_with_q(P["mu_pred"], L[i], 41.0) for i in (1, 2, 3, 3)])
print("printed H^1..H^4 against stale q:", verdict("H", stale), "| against each landmark's own q:", verdict("H", fresh))

# %% [markdown]
# **Verdict:** with each landmark's own $q$ the printed $H^1$ and $H^2$ differ; with the stale $q = 41$ they agree (M4).

# %% [markdown]
# ## m5 the measurement covariance
# **Printed:** nothing: the handout never gives $Q$. **Mistaken computation:** none; the numbers imply a value.
# The five-block update with $Q = \mathrm{diag}(0.001, 0.001)$ (variances) and **+ Q** in step 12 reproduces the
# printed batch $\Sigma$ to every printed digit; $\mathrm{diag}(0.01, 0.01)$ does not.

# %%
show_printed("printed batch Sigma", "Sigma_batch")
show_computed("five blocks, Q = diag(0.001, 0.001)", "Sigma_batch", five["Sigma"], note=verdict("Sigma_batch", five["Sigma"]))
other = five_block_update(P["mu_pred"], P["Sigma_pred"], P["z_noisy"], L, np.diag([0.01, 0.01]))
show_computed("five blocks, Q = diag(0.01, 0.01) ", "Sigma_batch", other["Sigma"], note=verdict("Sigma_batch", other["Sigma"]))
show_computed("correct batch Sigma", "Sigma_batch", ex["batch"]["Sigma"], note=verdict("Sigma_batch", ex["batch"]["Sigma"]))

# %% [markdown]
# **Verdict:** the handout's $Q$ is $\mathrm{diag}(0.001, 0.001)$ (M5); the reference case uses it. (The correct
# batch $\Sigma$ has a zero $x$-$y$ term: the four landmarks are symmetric about the $x$ axis.)

# %% [markdown]
# ## m6 the printed batch result
# **Printed:** batch $\mu = [1.75, 0.75, 0.75]$ and $\Sigma$ (M5). **Mistaken computation:** step 14 of the
# five-block update at the predicted pose $[1, 0, 0]$, $\mu = \hat\mu + K(z - \hat z)$ with the five-block
# arrays and $n_1 = 0$. **Correct:** the reference batch update.

# %%
innovation = five["z"] - five["z_hat"]  # no wrapping: atan bearings on both sides
show("five-block innovation z - z_hat (10,)", innovation, 3)
show("K (z - z_hat)", five["K"] @ innovation, 4)
show_printed("printed batch mu", "mu_batch")
show_computed("five blocks, n1 = 0", "mu_batch", five["mu"], note=verdict("mu_batch", five["mu"]))
show_computed("correct batch mu", "mu_batch", ex["batch"]["mu"], note=verdict("mu_batch", ex["batch"]["mu"]))
gap = np.abs(np.round(five["K"][:, 2:], 2) - P["K_batch"])
print("K entries whose rounding differs from the printed digits:", fmt(five["K"][:, 2:][gap > 0.005], 4))

# %% [markdown]
# **Verdict:** the printed batch result is the five-block update (M6). The correct batch update moves the pose by
# about 2 cm, not 1 m: $\mu \approx [1.0166, -0.0844, -0.0844]$.

# %% [markdown]
# ## m7 the leftover landmark-1 update
# **Printed:** "incremental, first landmark" $K^1$, $\mu^1$, $\Sigma^1$. **Mistaken computation:** one *more*
# update with landmark 1, made after the batch, starting from the batch result and re-linearised there (the
# state was not reset between the two runs), with the reading $n_1$ (0) and the atan bearing
# (`ekfteach.lecture.errata.leftover_landmark1_update`). Step by step:

# %%
mu_b, Sigma_b = five["mu"], five["Sigma"]
H1 = measurement_jacobian(mu_b, L[0])
S1 = H1 @ Sigma_b @ H1.T + MEASUREMENT_COV
show("linearised at the five-block batch mu", mu_b, 5)
show("H (landmark 1, step 11)", H1, 4)
show("S = H Sigma H^T + Q (step 12)", S1, 4)
show("z_hat (atan, step 10)", measure_atan(mu_b, L[0]), 4)
left = leftover_landmark1_update(mu_b, Sigma_b, [0.0, 0.0], L[0], MEASUREMENT_COV)
show_printed("printed K^1", "K1")
show_computed("leftover K", "K1", left["K"], note=verdict("K1", left["K"]))
show_computed("correct K^1", "K1", ex["incremental"][0]["K"], note=verdict("K1", ex["incremental"][0]["K"]))
show_printed("printed mu^1", "mu1")
show_computed("leftover mu, n1 = 0", "mu1", left["mu"], note=verdict("mu1", left["mu"]) + "; depends on the unknown n1")
show_computed("correct mu^1", "mu1", ex["incremental"][0]["mu"], note=verdict("mu1", ex["incremental"][0]["mu"]))
show_printed("printed Sigma^1", "Sigma1")
show_computed("leftover Sigma", "Sigma1", left["Sigma"], note=verdict("Sigma1", left["Sigma"]))
show_computed("correct Sigma^1", "Sigma1", ex["incremental"][0]["Sigma"], note=verdict("Sigma1", ex["incremental"][0]["Sigma"]))

# %% [markdown]
# **Verdict:** the printed $K^1$ agrees with the leftover update; $\Sigma^1_{xx}$ (2.864e-4, printed 0.00029) and
# $\Sigma^1_{yy}$ (9.910e-5, printed 9.90978e-5) agree to about 4 digits, the cross terms do not, and $\mu^1$
# depends on the unknown $n_1$ and agrees only in size (M7). The correct first incremental update is far from
# all of them: it starts from the prediction, whose covariance is 30 to 80 times larger than the five-block
# batch result the leftover update starts from.

# %% [markdown]
# ## m8 the incremental result is a copy
# **Printed:** incremental $\mu^4$, $\Sigma^4$. **Mistaken computation:** none: they are the batch values, copied.
# No incremental run can produce them after the printed $\Sigma^1$: updates only shrink a covariance, and the
# printed $\Sigma^1$ has the *smaller* diagonal.

# %%
print("printed mu^4 is the printed batch mu, token for token:", handout.PRINTED_TEXT["mu4"] == handout.PRINTED_TEXT["mu_batch"])
print("printed Sigma^4 is the printed batch Sigma:", handout.PRINTED_TEXT["Sigma4"] == handout.PRINTED_TEXT["Sigma_batch"])
print("diagonal of printed Sigma^1 below that of printed Sigma^4:", bool(np.all(np.diag(P["Sigma1"]) < np.diag(P["Sigma4"]))))
show_printed("printed Sigma^4", "Sigma4")
show_computed("correct Sigma^4", "Sigma4", ex["incremental"][3]["Sigma"], note=verdict("Sigma4", ex["incremental"][3]["Sigma"]))
show_computed("correct mu^4", "mu4", ex["incremental"][3]["mu"], note=verdict("mu4", ex["incremental"][3]["mu"]))

# %% [markdown]
# **Verdict:** the printed incremental result is a copy of the batch one (M8). The correct incremental result
# ends about $3 \times 10^{-4}$ m from the correct batch one ([notebook 04](04_batch_update.ipynb)).

# %% [markdown]
# ## the box step 8 sigma and delta
# Step 8 calls the offset $\sigma = [\sigma_x, \sigma_y]$, then steps 9-11 use $\delta_x, \delta_y$: it is one
# vector, $\delta = m - (\hat\mu_x, \hat\mu_y)$. (The name $\sigma$ also clashes with the standard deviations
# of step 6.) A naming mistake: nothing to compute.
#
# ## the box step 6 standard deviations used as variances
# Step 6 writes $Q = \mathrm{diag}(\sigma_r, \sigma_\psi)$, with standard-deviation names, but a covariance holds
# variances, and the numbers used $Q = \mathrm{diag}(0.001, 0.001)$ as variances (M5): standard deviations of
# about 0.032.
#
# ## the box step 11 signs
# The box prints $H = \frac1q\begin{bmatrix}\sqrt q\,\delta_x & -\sqrt q\,\delta_y & 0 \\ \delta_y & \delta_x & -1\end{bmatrix}$.
# Its signs are wrong and it divides the $-1$ by $q$; the derivative is the textbook $H$
# ([notebook 02](02_measurement.ipynb) derives it and checks it against a finite difference). The printed
# $H^i$ follow the textbook form.

# %%
show("box H, landmark 1 at mu_hat", box_jacobian(P["mu_pred"], L[0]), 4)
show("textbook H                 ", measurement_jacobian(P["mu_pred"], L[0]), 4)

# %% [markdown]
# ## the box step 12 minus q
# With $H\hat\Sigma H^T - Q$ the filter treats the sensor as if its noise were negative: the innovation
# covariance comes out smaller than the prediction's own spread, and the gain too large. Once $\Sigma$ is as
# tight as the sensor (after the batch update, say), $H\Sigma H^T - Q$ is not even positive definite, and
# its "inverse" flips the sign of the correction. The printed numbers used + Q (M5).

# %%
m1 = L[0]
for label, mu, Sigma in [("prior", ex["mu_pred"], ex["Sigma_pred"]), ("after batch", ex["batch"]["mu"], ex["batch"]["Sigma"])]:
    H1 = measurement_jacobian(mu, m1)
    show(f"{label}: eigenvalues of H Sigma H^T - Q", np.linalg.eigvalsh(H1 @ Sigma @ H1.T - ex["Q"]), 4)
    show(f"{label}: eigenvalues of H Sigma H^T + Q", np.linalg.eigvalsh(H1 @ Sigma @ H1.T + ex["Q"]), 4)

# %% [markdown]
# ## the box steps 12 to 15 read literally
# Read literally, the box computes every gain from the prior $\hat\Sigma$ and then sums the corrections:
# $\mu = \hat\mu + \sum_i K^i(z^i - \hat z^i)$, $\Sigma = (I - \sum_i K^iH^i)\hat\Sigma$. Each landmark acts as if
# it were the only one, so $\mu$ is over-corrected and $\Sigma$ is no longer a covariance (a negative
# eigenvalue). Incremental mode must update $\mu$ and $\Sigma$ after each landmark
# ([notebook 03](03_incremental_update.ipynb)); batch mode stacks them ([notebook 04](04_batch_update.ipynb)).

# %%
lit = literal_box_update(ex["mu_pred"], ex["Sigma_pred"], ex["z_noisy"], L, ex["Q"],
                         measure, measurement_jacobian, bearing_residual)
show("mu, literal box", lit["mu"], 4)
show("mu, batch      ", ex["batch"]["mu"], 4)
show("eigenvalues of Sigma, literal box", np.linalg.eigvalsh((lit["Sigma"] + lit["Sigma"].T) / 2), 4)

# %% [markdown]
# ## Exercises
# Each exercise has a cell to start from; the answers are hidden under **Answer** and in collapsed solution
# cells: try first. The mistaken computations are functions of `ekfteach.lecture.errata` (imported above):
# `five_block_update(mu_hat, Sigma_hat, z, landmarks, Q, n1=(0, 0))` returns the five-block `H`, `z_hat`,
# `z`, `K`, `mu`, `Sigma`; `leftover_landmark1_update(mu, Sigma, reading, landmark, Q)` the M7 update.
#
# **1.** Pass `n1=[0.05, -0.02]` (a noise-sized first block) to `five_block_update`. How much do the batch
# $\mu$ (give `five_n1["mu"] - five["mu"]`) and the leftover $\mu^1$ move? Why can no choice of $n_1$ change the
# printed $\Sigma$?

# %%
five_n1 = five_block_update(P["mu_pred"], P["Sigma_pred"], P["z_noisy"], L, MEASUREMENT_COV, n1=[0.05, -0.02])
left_n1 = leftover_landmark1_update(five_n1["mu"], five_n1["Sigma"], [0.05, -0.02], L[0], MEASUREMENT_COV)

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_06_1 = five_n1["mu"] - five["mu"]  # how far the batch mu moves; left_n1["mu"] - left["mu"] for mu^1

# %%
print(check_answer("06.1", answer_06_1))

# %% [markdown]
# <details><summary>Answer</summary>
#
# The batch $\mu$ moves by $K_{:,1:2}\, n_1$ (the first two columns of the 3x10 gain times $n_1$): about
# $[-0.011, -0.0026, -0.0026]$. The leftover $\mu^1$ moves more, about $[-0.018, -0.0039, -0.0039]$, since the same
# $n_1$ is its reading too. $\Sigma$ does not depend on any
# reading: $\Sigma = (I - KH)\hat\Sigma$ uses only $H$, $\hat\Sigma$ and $Q$. So the printed $\Sigma$ pins down the
# five-block structure and $Q$, while $n_1$ stays unknown (which is why $\mu^1$ agrees only in size).
# </details>
#
# **2.** Fix only M3 (four blocks, landmarks 1-4 paired with their own readings) but keep atan and the stale
# $q$. Which printed numbers still agree (give the four-block $\mu$)? Build the four-block $H$ with `jacobian_with_q(P["mu_pred"], m, 41.0)`,
# $\hat z$ with `measure_atan`, and update from `P["mu_pred"]`, `P["Sigma_pred"]`.

# %%
H4 = np.vstack([jacobian_with_q(P["mu_pred"], m, 41.0) for m in L])
z_hat4 = np.concatenate([measure_atan(P["mu_pred"], m) for m in L])

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
K4 = P["Sigma_pred"] @ H4.T @ np.linalg.inv(H4 @ P["Sigma_pred"] @ H4.T + np.kron(np.eye(4), MEASUREMENT_COV))
answer_06_2 = P["mu_pred"] + K4 @ (P["z_noisy"].ravel() - z_hat4)  # the four-block mu; compare with verdict(...)

# %%
print(check_answer("06.2", answer_06_2))

# %% [markdown]
# <details><summary>Answer</summary>
#
# None of them: `verdict("z_hat", ...)`, `verdict("H", ...)`, `verdict("K_batch", K4)`, `verdict("mu_batch", ...)` and
# `verdict("Sigma_batch", ...)` all say "differs". With four blocks each reading meets its own
# landmark's prediction, so the innovations are small (below 0.13) and $\mu$ ends near $[1.014, -0.084, -0.084]$,
# close to the correct batch result, not to the printed $[1.75, 0.75, 0.75]$; and the $H$ of landmarks 1-4 are
# not the printed ones (those are of landmarks 2, 3, 4, 4). It takes all three mistakes together to
# reproduce the printed digits, which is what makes the explanation convincing.
# </details>
#
# **3.** The printed $\Sigma^1$ has a smaller diagonal than the printed $\Sigma^4$. Explain why that alone proves
# $\Sigma^4$ is not the result of three more updates.
#
# <details><summary>Answer</summary>
#
# Each update subtracts a positive semi-definite matrix: $\Sigma^+ = \Sigma - K S K^T$, so no diagonal entry can
# grow. Three updates after $\Sigma^1$ would end with $\Sigma^4_{xx} \le 0.00029$, but the printed value is 0.00032
# (and 0.000122 against 9.90978e-5 for $y$). The printed incremental numbers cannot come from one run.
# </details>
