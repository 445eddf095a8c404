# Lidar faults over the online city mission (city.yaml, test_city): a share of the 720 beams
# lost (no return) or returning at a random range, three noise seeds each, with the map's
# occupancy threshold at OctoMap's default (one return makes an obstacle) and at 0.75 (two
# returns in a row do: stray returns stay out of the map). Lidar faults exist
# only where there is a lidar, so this is the online half of the fault study (faults.yaml flies
# rotor losses offline).
#   python -m geoflight.campaign data/campaigns/lidar_faults.yaml --out out/lidar_faults
name: lidar_faults
scenario: ../city.yaml
grid:
  faults.lidar.dropout_fraction: [0, 0.3, 0.6]
  faults.lidar.spurious_fraction: [0, 0.01]
  map.occupancy_threshold: [0.5, 0.75]
repetitions: 3
