# Faults over the offline missions (gazebo_offline, simulink_offline, dynamic_apf, all flown on
# the ArDrone's rotors so that a rotor can fail): a rotor that loses 20 % or 40 % of its thrust
# 10 s into the flight, with and without 2 cm of noise on the measured position, three noise
# seeds each. lidar_faults.yaml flies the lidar's faults online.
#   python -m geoflight.campaign data/campaigns/faults.yaml --out out/faults
name: faults
scenario: [../gazebo_offline.yaml, ../simulink_offline.yaml, ../dynamic_apf.yaml]
set:
  plant.actuators: rotors
grid:
  faults.rotors:
    - []
    - [{rotor: 1, effectiveness: 0.8, start_s: 10}]
    - [{rotor: 1, effectiveness: 0.6, start_s: 10}]
  faults.state_noise.position_sigma_m: [0, 0.02]
repetitions: 3
