# Quarter car with a semi-active damper: the shipped quarter car (quarter-car.yaml, every value ASSUMED,
# issue 11) whose passive damper is replaced by a controllable one, c in [c_min, c_max], under clipped
# skyhook control (Karnopp et al. 1974): c follows c_sky·ż_body/v_rel when ż_body·v_rel > 0, else c_min.
# c_min = 300 and c_max = 4000 N·s/m (a magnetorheological damper's range), c_sky = 3.5 kN·s/m: ASSUMED.
# The linear analyses (spectral ride, FRF, modes) see the damper at c_min (docs/control.md); only the
# time domain is the semi-active ride.
schema: 1
name: quarter-car-active-semi
description: Quarter car with a semi-active clipped-skyhook damper (ASSUMED values, issue 11)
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
    normal: { stiffness: 2.0e4, damping: 0.0 }                # ASSUMED (issue 11); the damper is `semi` below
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
  - name: semi
    a: { link: body }
    b: { link: wheel }
    controller:
      type: semi-active
      sensor: body
      direction: z
      c_sky: 3500.0                                           # N·s/m, ASSUMED
      c_min: 300.0                                            # N·s/m, ASSUMED
      c_max: 4000.0                                           # N·s/m, ASSUMED
preload: hold
