"""Partitioned coupling of the half-car and a liquid: tank motion, liquid loads, fluids, waveform iteration.

Method and derivations: ``docs/model/coupled.md``. Axes are those of the CFD
case and the half-car (``docs/model/halfcar.md``): x along the tank, y
lateral (positive towards the right wheel), z up; the tank frame is the
body frame with origin O, the tank bottom centre, which is the half-car's
roll centre. The roll angle ``theta`` is a rotation about +x (right side up).

Modules, each importing only those above it in this list (and ``vehicle``, ``cfd``, ``lti``, ``tank``,
``config``; never ``stages``, whose coupled stages use this package):

- :mod:`.motion`: the tank motion (:class:`~.motion.TankMotion`, effective gravity, Eq. C1) and its
  OpenFOAM acceleration table;
- :mod:`.loads`: the liquid's loads on the tank, their rigid part (Eqs. C2, C3) and sloshing part;
- :mod:`.halfcar`: the half-car (liquid rigid) driven by the sloshing part as generalised forces;
- :mod:`.fluids`: fluid adapters, tank motion -> total loads: the equivalent model (a stand-in with a
  known coupled solution) and OpenFOAM interFoam;
- :mod:`.schemes`: :func:`~.schemes.couple`, the waveform iteration of half-car and fluid (constant,
  Aitken and IQN-ILS relaxation).
"""
