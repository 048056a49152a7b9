"""The lecture's core: the motion and measurement models (Algorithm 1) and the filters on them
(the EKF of the handout, the UKF and particle filter of the next lecture, data association)."""
