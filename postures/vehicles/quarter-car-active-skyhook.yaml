# Quarter car with an ideal skyhook: the shipped quarter car (quarter-car.yaml, every value ASSUMED, issue
# 11) with its passive damper, plus an actuator between body and wheel whose force is −c_sky·ż_body (the
# body's absolute vertical velocity; Karnopp, Crosby & Harwood 1974, J. Eng. Ind. 96:619). c_sky = 3.5 kN·s/m
# is ASSUMED: ζ ≈ 0.7 of the body on the suspension spring (2·0.7·√(20 kN/m · 300 kg) ≈ 3.4 kN·s/m).
# Actuator lag and limit as quarter-car-active.yaml (ASSUMED). docs/control.md.
schema: 1
name: quarter-car-active-skyhook
description: Quarter car with an ideal active skyhook (ASSUMED values, issue 11)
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
  - name: skyhook
    a: { link: body }
    b: { link: wheel }
    tau: 0.02                                                 # s, ASSUMED actuator lag
    limit: 3000.0                                             # N, ASSUMED force limit
    controller:
      type: skyhook
      sensor: body
      direction: z
      c_sky: 3500.0                                           # N·s/m, ASSUMED (ζ ≈ 0.7)
preload: hold
