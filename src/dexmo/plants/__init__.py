"""Plants that run the Table I controllers of :mod:`dexmo.controllers`.

* :mod:`dexmo.plants.quasistatic`: the ground-plane geometry of Fig. 4, fast and exact, MuJoCo-free;
* :mod:`dexmo.plants.mujoco`: the simulated uBot-5 in MuJoCo (imports MuJoCo).

Both implement :class:`dexmo.knuckle.plant.Plant`. Import the subpackage you need: this package
imports neither, so that learning on the quasi-static plant never loads MuJoCo.
"""
