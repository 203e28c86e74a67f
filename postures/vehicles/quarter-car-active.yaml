# Active quarter car: the shipped quarter car (quarter-car.yaml, every value ASSUMED, issue 11) with a
# force actuator in parallel with the passive suspension, between the body and the wheel, under PID
# control of the body's vertical velocity (docs/control.md). The seed study (Rajalakshmi et al. 2017, a
# 7-DoF body on a PID-controlled quarter car) is not available offline: the controller is the standard
# parallel form u = K_P (e + ∫e/T_i + T_d ė), e = −v_body, and its gains are not the paper's.
# Actuator lag tau and force limit are ASSUMED (a hydraulic actuator of a few tens of ms, 3 kN).
schema: 1
name: quarter-car-active
description: Quarter car with a PID-controlled active suspension (ASSUMED values, issue 11)
model: ../../models/vehicles/quarter-car.urdf
gravity: 9.80665
roots:
  - { link: body, position: [0.0, 0.0, 0.6], free: [z] }
  - { link: wheel, position: [0.0, 0.0, 0.3], free: [z] }
joints: {}
supports:
  road: { input: road }
couplings:
  - name: suspension
    a: { link: body }
    b: { link: wheel }
    normal: { stiffness: 2.0e4, damping: 1.5e3 }              # ASSUMED (issue 11)
  - name: tyre
    a: { link: wheel, point: [0.0, 0.0, -0.3] }
    b: { support: road }
    normal: { stiffness: 1.8e5, damping: 0.0 }                # ASSUMED (issue 11), undamped
    unilateral: true
inputs:
  road: [z]
sensors:
  body: { link: body }
  wheel: { link: wheel }
actuators:
  - name: active
    a: { link: body }
    b: { link: wheel }                                        # pushes the body up, the wheel down
    tau: 0.02                                                 # s, ASSUMED actuator lag
    limit: 3000.0                                             # N, ASSUMED force limit
    # kp, ti, td tuned by seatdyn tune (Ziegler–Nichols no-overshoot rule on the linear closed loop: K_u = 4.216439e4, T_u = 1.161449e-1 s)
    controller:
      type: pid
      ti: 5.807247e-2
      td: 3.871498e-2
      sensor: body
      direction: z
      measure: velocity
      kp: 8.432877e3
preload: hold
