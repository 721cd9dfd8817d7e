"""Joint-torque and thermal analysis of postures and gaits (Sec. IV: the static analysis the
authors ran in simulation to specify the uBot-6's arm drives).

* :mod:`~dexmo.analysis.torques`: the joint torques that hold the robot still, from MuJoCo's
  inverse dynamics with the measured contact forces;
* :mod:`~dexmo.analysis.thermal`: a first-order winding-temperature model per drive;
* :mod:`~dexmo.analysis.gait`: the converged configurations of a learned gait posed in physics,
  their static torques, and the drives' temperatures over gait cycles.
"""
