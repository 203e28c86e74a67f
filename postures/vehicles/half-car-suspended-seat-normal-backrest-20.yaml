# Assembly (docs/ride.md, "Assemblies"): postures/normal-backrest-20.yaml on a generic suspension seat in
# the half car. The seat (15 kg) slides along the body's z axis on a spring and damper, ours, every value
# ASSUMED (issue 11): tuned to 2 Hz with the occupant (73.2 + 15 kg: k = (2π·2)²·88.2 = 1.4e4 N/m) at a
# damping ratio of 0.3 (c = 2·0.3·√(k·m) = 670 N·s/m), the order of passive suspension seats. The
# Silva et al. (2025) seat suspension is not used: its parameters are not available offline. The seat pan
# and backrest ride on the seat; the floor stays on the body where the posture has it (0.45 m ahead of and
# 0.42 m below the seat pan), so SEAT = a_w(seat_pan, Wk) / a_w(floor, Wk) is the seat's isolation.
schema: 1
name: half-car-suspended-seat-normal-backrest-20
description: Half car with the normal-backrest-20 occupant on a generic suspension seat (ASSUMED, issue 11)
vehicle: half-car.yaml
occupant: ../normal-backrest-20.yaml
mount:
  link: body
  point: [0.2, 0.0, 0.0]     # ASSUMED, as half-car-normal-backrest-20.yaml
  pitch_deg: 0.0
  supports:
    floor: { link: body }
seat_suspension:
  name: seat
  mass: 15.0                                   # ASSUMED
  spring: { stiffness: 1.4e4, damping: 670 }   # ASSUMED, see above
sensors:
  seat_pan: { support: seat_pan }
  floor: { support: floor }
