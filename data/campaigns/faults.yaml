# Faults over the offline Gazebo mission: a rotor that loses 20 % or 40 % of its thrust 10 s into
# the flight, with and without noise on the measured state, each flown with three noise seeds.
#   python -m geoflight.campaign data/campaigns/faults.yaml --out out/faults
name: faults
scenario: ../gazebo_offline.yaml
grid:
  faults.rotors:
    - []
    - [{rotor: 1, effectiveness: 0.8, start_s: 10}]
    - [{rotor: 1, effectiveness: 0.6, start_s: 10}]
  faults.state_noise.position_sigma_m: [0, 0.02]
repetitions: 3
