# Assembly (docs/ride.md, "Assemblies"): the occupant posture normal-backrest-20 on a rigid seat in the
# half car, without copying either file. The occupant's seat frame (its seat-pan point, where the ischial
# tuberosities sit) is fixed on the half car's sprung body 0.2 m ahead of its centre of mass, level with it
# (ASSUMED: a driver's seat a little ahead of the centre of mass of a generic passenger car); the seat pan,
# backrest and footrest of the posture become frames fixed on the body where the posture has them, so the
# floor is 0.45 m ahead of and 0.42 m below the seat pan, on the same body. The occupant's sensors keep
# their names (head, t1, l3, pelvis, viscera); `seat_pan` and `floor` are the body's motion under them, so
# `seatdyn ride` reports SEAT = a_w(seat_pan, Wk) / a_w(floor, Wk).
schema: 1
name: half-car-normal-backrest-20
description: Half car with the normal-backrest-20 occupant on a rigid seat (ASSUMED mount, issue 11)
vehicle: half-car.yaml
occupant: ../normal-backrest-20.yaml
mount:
  link: body
  point: [0.2, 0.0, 0.0]     # ASSUMED, see above
  pitch_deg: 0.0
sensors:
  seat_pan: { support: seat_pan }
  floor: { support: floor }
