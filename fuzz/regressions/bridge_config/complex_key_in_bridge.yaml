bridge:
  period: 0.001
  [x]: 1
