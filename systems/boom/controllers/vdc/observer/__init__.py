"""Dynamic observer of the flexible boom's tip deflection (thesis App. B, Sec. 5.2.4, 6.1).

Every 2 ms control sample the observer turns the sensors of
:class:`systems.boom.measurements.Measurements` - the quantised encoder angle θ
(eq. 6.1), the three IMU gyro rates (noisy, biased MEMS) and, optionally, the
accelerometers - into the tip deflection y_t of eq. 5.22 (transverse to the
undeformed line through the clamp at angle θ, so the arc tip position is
``p = L θ + y_t``), the tip slope φ_t relative to that line, their rates, the
filtered θ, θ̇, θ̈, the bias-free gyro predictions (the thesis' accuracy check
of App. B) and the gyro biases.  Pure numpy/scipy; the plant is never read:
beam and tip load are the controller's assumptions, passed to
:meth:`BoomObserver.from_params`.

Use::

    obs = BoomObserver.from_params(params.BoomParams(), params.ClosedChainGeometry())
    obs.reset(first_meas)                  # boom at rest
    est = obs.update(meas)                 # every sample, ~5 µs
    p = obs.tip_arc_m(est)                 # eq. 5.22

Model (App. B eq. 1-6)
----------------------
The flexible span is the clamped Euler-Bernoulli beam of :mod:`fem` in the
frame rotating with the boom link, ``M q̈ + C q̇ + K q = −M_qθ θ̈ − r g cos θ``
(``r`` includes the tip mass), with 6 Hermite elements (the IMUs at 1/3, 2/3
and 3/3 of the span are nodes 2, 4, 6) reduced to its first 3 clamped-free
modes (1.16, 18.2, 55.9 Hz).  Modal damping is the Rayleigh pair of eq. 4.35
fitted to ``BoomParams.damping_ratios`` at modes 1-2.  Higher modes and a
static (residual-flexibility) correction are not needed: mode 1 carries
99.98 % of the static tip deflection, modes 4+ < 1 µm, and 2, 3 or 4 modes
give the same errors (table below).

* Tip load.  The thesis fed "the load force at the tip" from a lookup table
  of the tip angle.  Here the FE model contains the tip mass, so its weight
  is part of the gravity vector ``r`` and the equivalent known input is
  ``u₁ = g cos θ_enc`` computed from the encoder each sample (gravity's
  component normal to the rigid line is exactly ``g cos θ`` whatever the
  deflection; the load on the beam is ``−r u₁``).  A different real load is a
  model error (see "Limitations").
* Axial gravity (P-δ).  ``g sin θ`` compresses the lifted beam (tip load plus
  beam weight), which softens it: +2.1 % static tip deflection at rest, +4.3 %
  at 50° (3.7 mm and 5.2 mm).  The linear FE of :mod:`fem` leaves this out;
  the plant (and the real boom) has it, and without it the static error on
  the MuJoCo plant is ~5 mm.  The geometric stiffness ``K_G``
  (:func:`geometric_stiffness`) is built into ``K − g sin θ_d K_G`` at the
  design angle θ_d = 40° (modes and frequencies at mid-workspace) and the
  static change away from θ_d enters as the second known input
  ``u₂ = g cos θ · g (sin θ − sin θ_d)`` with ``B₂ = −M⁻¹ K_G K_d⁻¹ r``
  (first order in sin θ − sin θ_d; the neglected term is < 0.05 mm).
* Base motion.  θ̈ drives the beam but is not measured, and differentiating
  the quantised encoder twice is hopeless (√6 σ_q/T² ≈ 30 rad/s² per sample).
  The rigid rotation is therefore part of the state (formulation (a)):
  ``x = [θ, θ̇, θ̈, η₁..₃, η̇₁..₃, b₁..₃]`` with θ̈ a random walk (white jerk),
  θ̈ loading the modes through ``Γ_θ = Φᵀ(−M_qθ)``.  Measurements:
  ``θ_enc = θ`` and ``gyro_k = θ̇ + φ̇_k + b_k`` (the gyro's absolute rate; the
  slope rate ``φ̇_k = Φ_φ,k η̇``).  All states are observable: θ from the
  encoder, θ̇ and θ̈ from θ's dynamics, the modes from the three gyros
  through their distinct mode shapes and the oscillator dynamics (an
  oscillator's position is observable from its rate), each bias from the
  difference between its gyro and the encoder-derived θ̇.  The gyros carry
  the fast rigid motion and the vibration, the encoder only the slow
  rigid angle, so quantisation is filtered instead of differentiated
  (a complementary filter falls out of the Riccati design).  Alternative
  "accel" (θ̈ white, θ̇ a random walk, correlated process noise on the modes)
  estimates equally well (table) but gives no θ̈ and cannot host the
  accelerometers.
* Gyro bias: one random-walk state per gyro.  Without it a 0.3-0.8 °/s bias
  costs ~50 mm (table); :meth:`BoomObserver.reset` at rest starts it at the
  gyro reading.

Noise and gain (App. B eq. 7-11)
--------------------------------
``Q = G W Gᵀ``: white jerk 10 rad/s³/√Hz; a white transverse acceleration
0.1 m/s²/√Hz on beam and tip (model error, loads the modes like gravity);
a 1e-3 floor per mode; bias random walk 0.3 °/s/√s (far above a real MEMS
drift, so that a steady-state gain still converges a bias error in ~2 s).
``R`` from the sensor specs as continuous intensities ``σ² T``: encoder
σ = q/√12 = 4.5e-5 rad; gyro 0.015 °/s/√Hz (industrial MEMS), σ = 0.24 °/s
per sample.  ``L = P Cᵀ R⁻¹`` with ``P`` from
``scipy.linalg.solve_continuous_are(Aᵀ, Cᵀ, Q, R)`` (duality, eq. 9-11),
solved in scaled units (:func:`vdc.estimation.continuous_kalman_gain`).  Observer poles: slowest
pair −1.5 ± 1.6j 1/s (mode 1), fastest −330 1/s.

Discretisation
--------------
The continuous observer ``x̂̇ = (A − LC) x̂ + [B − LD, L] [u; y]`` is
discretised exactly for T = 2 ms with a first-order (triangle) hold of
``[u; y]`` between samples (Van Loan block exponential with
:func:`scipy.linalg.expm`): ``x̂_k = Φ x̂_{k−1} + Γ_prev ŵ_{k−1} + Γ_now ŵ_k``,
so the estimate at t_k already uses the sample at t_k.  Exact ZOH
(``discretisation="zoh"``) lags by about a sample and is worse (table).
``Φ = expm((A − LC) T)`` has all eigenvalues inside the unit circle (largest
modulus 0.997) because ``A − LC`` is Hurwitz.  :meth:`BoomObserver.update`
is one precomputed (nx + outputs) × (nx + 2 nw) matrix-vector product,
12 states, ~5 µs per sample (``python -m systems.boom.controllers.vdc.bench_observer``); the ARE and
``expm`` run once in the constructor (~30 ms).

Accelerometers (optional, ``use_accelerometers``)
-------------------------------------------------
The IMU's specific force in its own frame (along, transverse) is modelled as
``g sin ψ + (Xθ̈ + v̈) sin φ − Xθ̇² − 2v̇θ̇ − vθ̈ − d ψ̈`` and
``g cos ψ + (Xθ̈ + v̈) cos φ + Xθ̇² sin φ − d ψ̇² − vθ̇²`` (ψ = θ + φ; X the
radius from the pivot; d the sensor's height above the axis, default the
section's top face as on the plant).  Its linear part at (θ_d, φ = 0)
enters C and D; the remainder is evaluated every sample at the model's
one-step prediction and subtracted (a constant-gain extended observer), so
the gain stays precomputed (~9 µs per sample).  They add the absolute
inclination (the static slope) to the gyros.  On the FE truth they halve the
noisy error, on the plant they do not help (its residual is large-deflection
geometry, not noise), and their bias maps one-to-one into the static slope
(1 mg ≈ 1 mrad ≈ 3 mm at the tip): with a 10 mg bias the gentle plant test
gives 1.5 mm RMS with accelerometers and 35 mm with the tip-force state,
against 0.5 mm without accelerometers.  Off by default.  With
``tip_force_state`` a random-walk tip-force disturbance (N) is added, which
the accelerometers' inclination makes observable: it recovers most of a tip
load error (``ObserverConfig.with_tip_load_estimation``) at the price of
accelerometer-bias sensitivity and worse tracking of violent vibration.

Measured errors (tip deflection, RMS/max mm for t ≥ 1 s, 3 seeds)
------------------------------------------------------------------
FE truth: 12-element :func:`fem.simulate_clamped` with the cubic
22.68° → 50° in 3 s, sensors from the FE states (linear model:
``axial_gravity=False``).  MuJoCo: :func:`systems.boom.model.build_plant` driven by a
stiff piston servo, "violent" = 20° lift in 1 s (±250 mm ringing), "gentle" =
13° in 2.5 s (±40 mm); "90 kg" = plant tip load 90 kg, observer 60 kg.
"n" = noisy: encoder rounded to 0.009°, gyro bias (0.5, −0.3, 0.8) °/s plus
σ = 0.24 °/s white noise, accelerometer σ = 0.024 m/s².

==================  =========  =========  =========  =========  =========  =========  ===========
case                FE         FE n       MJ viol.   MJ viol. n MJ gentle  MJ gent. n MJ 90 kg n
==================  =========  =========  =========  =========  =========  =========  ===========
default             0.00/0.04  0.32/1.37  1.06/2.64  1.11/3.21  0.26/0.54  0.45/1.56  74.3/92.6
base "accel"        0.08/0.21  0.30/1.16  0.95/1.67  0.99/2.20  0.24/0.41  0.39/1.34  74.3/92.3
ZOH                 0.14/0.35  0.38/1.54  1.22/2.98  1.27/3.52  0.27/0.51  0.48/1.61  74.3/92.6
2 modes             0.01/0.05  0.32/1.37  1.06/2.64  1.11/3.19  0.26/0.54  0.45/1.57  74.3/92.6
4 modes             0.00/0.04  0.32/1.36  1.06/2.64  1.11/3.22  0.26/0.54  0.45/1.57  74.3/92.6
no P-δ              0.00/0.04  0.32/1.37  5.18/9.15  5.19/9.90  4.56/5.32  4.58/6.04  78.9/97.6
no bias states      0.00/0.01  47.4/66.9  0.64/1.45  47.6/67.8  0.20/0.29  47.9/67.8  124/144
accelerometers      0.00/0.01  0.17/0.61  1.40/3.69  1.41/3.96  0.31/0.71  0.35/1.00  72.6/92.7
acc. + tip force    0.04/0.06  0.29/0.83  8.02/18.1  8.03/18.2  1.11/2.39  1.11/2.56  8.3/21.3
==================  =========  =========  =========  =========  =========  =========  ===========

The remaining plant error of the default grows with the square of the
vibration amplitude (large-deflection kinematics the linear beam lacks).
From a wrong start (undeformed beam, zero biases: 172 mm off) the error is
~7 mm after 2 s and < 3 mm after 3 s (mode-1 observer pole ≈ −1.5 1/s).

Limitations
-----------
The static deflection comes from the model's gravity load: the rate sensors
cannot see a constant deflection offset.  A heavier real tip load than
assumed (90 kg vs 60 kg) shifts the static deflection by ~75 mm and mode 1
from 1.16 to 0.98 Hz, and the default observer is off by about that much.
Pass the right load to :meth:`BoomObserver.from_params`, or fuse calibrated
accelerometers with the tip-force state.

Modules
-------
:mod:`~systems.boom.controllers.vdc.observer.config` (:class:`ObserverConfig`),
:mod:`~systems.boom.controllers.vdc.observer.model` (the FE modal model and the state space),
:mod:`~systems.boom.controllers.vdc.observer.design` (noise model, Riccati gain, discretisation:
:func:`design_observer`, :class:`ObserverDesign`) and
:mod:`~systems.boom.controllers.vdc.observer.runtime` (:class:`BoomObserver`, :class:`ObserverEstimate`).
The boom-independent steps (modal truncation, noise intensities, Kalman gain,
exact discretisation) are in :mod:`vdc.estimation`.
"""

from systems.boom.params.constants import ENCODER_RESOLUTION_RAD
from systems.boom.controllers.vdc.observer.config import ObserverConfig
from systems.boom.controllers.vdc.observer.design import ObserverDesign, design_observer
from systems.boom.controllers.vdc.observer.model import geometric_stiffness
from systems.boom.controllers.vdc.observer.runtime import BoomObserver, ObserverEstimate

__all__ = [
    "ENCODER_RESOLUTION_RAD",
    "BoomObserver",
    "ObserverConfig",
    "ObserverDesign",
    "ObserverEstimate",
    "design_observer",
    "geometric_stiffness",
]
