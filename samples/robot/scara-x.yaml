# The reference arm of scara.yaml built with today's Dynamixel X-series servos (Protocol 2.0):
# the same links and limits; d1's lead screw turns at up to 48 rpm, within the XL430-W250's
# 61 rpm (an XM430-W350 reaches only 46). Keys are documented in robot/README.md.
name: reference-scara-x
links: {l1_mm: 30, l2_mm: 130, l3_mm: 110, l4_mm: 30}
joints:
  d1:
    type: prismatic
    lead_mm_per_rev: 5
    limits: {min_mm: 0, max_mm: 30, velocity_mm_s: 4, acceleration_mm_s2: 20}
    servo: {model: XL430-W250, id: 1, mode: multi-turn, zero_tick: 0, sign: 1}
  theta2:
    type: revolute
    limits: {min_deg: -150, max_deg: 150, velocity_deg_s: 90, acceleration_deg_s2: 360}
    servo: {model: XM430-W350, id: 2, zero_tick: 2048, sign: 1}
  theta3:
    type: revolute
    limits: {min_deg: -150, max_deg: 150, velocity_deg_s: 90, acceleration_deg_s2: 360}
    servo: {model: XM430-W350, id: 3, zero_tick: 2048, sign: 1}
  theta4:
    type: revolute
    limits: {min_deg: -145, max_deg: 145, velocity_deg_s: 120, acceleration_deg_s2: 600}
    servo: {model: XL430-W250, id: 4, zero_tick: 2048, sign: 1}
