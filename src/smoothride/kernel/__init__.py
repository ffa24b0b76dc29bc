"""The compiled kernels (numba): the model right-hand sides and the integrators.

Every kernel takes SI floats and arrays only (packed as :mod:`~smoothride.kernel.layout` says),
is compiled on its first call and cached on disk; importing this package, or its layout,
compiles nothing and does not import numba.

Where each equation of the thesis is computed:

=====================  ========================================  ==========================================
Equation               What                                      Function
=====================  ========================================  ==========================================
eq. 2.1                body: m1 x'' = F + k (y - x)              :func:`model.evaluate_at`
eq. 2.2                wheel: m2 y'' = Kt (z - y) - F - k (y-x)  :func:`model.evaluate_at`
(road input)           road height z(t)                          :func:`road.road_height`
eq. 2.5                damper force F(V, m)                      :func:`orifice.damper_linear`,
                                                                 :func:`orifice.damper_total`
                                                                 (blow-off, Coulomb friction);
                                                                 :func:`orifice.damper_force`
eqs. 2.6-2.7           orifice ratio m = A / (Ac + Av)           :func:`valve.valve_area`,
                                                                 :func:`model.evaluate_at`
eq. 2.8                valve: r'' = y'' - a_th + ...             :func:`valve.valve_acceleration`,
                                                                 :func:`valve.valve_rhs`
eq. 2.9                body jerk x''' = (k V + dF/dt) / m1       :func:`orifice.damper_rate`,
                                                                 :func:`model.evaluate_at`
(valve stops)          0 <= r <= r_max as events                 :mod:`events`
(damper concepts)      right-hand side of each concept           :func:`model.concept_at`
(linear damper)        F = c V                                   :func:`model.concept_at`
(skyhook, groundhook)  F_target = -c_sky x', +c_ground y'        :func:`concepts.target_force`
(semi-active laws)     the branch the law commands: skyhook,     :func:`concepts.law_branch`,
                       groundhook, ADD, mixed SH-ADD             :func:`switches.commanded`
(actuator)             c' = omega_a (c_cmd - c), rate limit R    :func:`concepts.command`,
                                                                 :func:`concepts.actuator_rate`,
                                                                 :func:`concepts.rate_regime`
(sliding mode)         Filippov's equivalent control on the      :func:`concepts.sliding_rate`,
                       ADD / SH-ADD surface x'' + mu x' = 0,     :func:`concepts.sliding_numerator`,
                       where it attracts from both sides         :func:`concepts.surface_slope`,
                                                                 :func:`concepts.rate_bounds`,
                                                                 :func:`concepts.sliding_branch`
(parallel inerter)     F = c V + b (y'' - x''), exact            :func:`concepts.inerter_relative_acceleration`,
                                                                 :func:`concepts.inerter_force_rate`
(series inerter)       F = c (V - q) = b q'                      :func:`model.concept_at`
(law switches)         branches, regimes and slides as events    :func:`switches.transition`,
                                                                 :func:`switches.switch_pending`,
                                                                 :func:`switches.first_switch`,
                                                                 :func:`switches.leave_surface`
eqs. D.1-D.4           half car / full car (rigid body)          :func:`vehicle.evaluate`
=====================  ========================================  ==========================================

The modules, in the order their imports run (each only imports those above it):

- :mod:`~smoothride.kernel.layout`: where each number lives in the packed arrays (no numba);
- :mod:`~smoothride.kernel.compiler`: numba's options, vector width and cache stamp, applied
  when the first compiled function is made;
- :mod:`~smoothride.kernel.concepts`: the damper concepts' force laws (linear, semi-active, inerter);
- :mod:`~smoothride.kernel.road`: the road's height and rate under the wheel;
- :mod:`~smoothride.kernel.body`: the body's and the wheel's accelerations, the tire's force (eqs. 2.1-2.2);
- :mod:`~smoothride.kernel.orifice`: the orifice damper's force and its rate (eq. 2.5, blow-off, friction);
- :mod:`~smoothride.kernel.valve`: the inertial valve's motion and opening (eqs. 2.6-2.8);
- :mod:`~smoothride.kernel.model`: the quarter car's right-hand side and outputs assembled (eqs. 2.1-2.9);
- :mod:`~smoothride.kernel.switches`: the semi-active laws' switches and sliding modes, located
  inside a step;
- :mod:`~smoothride.kernel.events`: the valves' stops, located inside a step, and what asks for an
  event of either kind;
- :mod:`~smoothride.kernel.rk4`: fixed-step RK4 of one case, split at events;
- :mod:`~smoothride.kernel.metrics`: ride metrics updated sample by sample;
- :mod:`~smoothride.kernel.batch`: many cases in parallel, metrics only;
- :mod:`~smoothride.kernel.vehicle`: the rigid body on corners, from the quarter car's parts;
- :mod:`~smoothride.kernel.roots`: the moduli of a quartic's roots (the step rule's modes).
"""
