# 100 cities drawn by generated_city.yaml's generate: section (seeds 1-100), each flown online
# as city.yaml flies test_city: lidar, OctoMap and the dynamic APF with the vortex escape.
#   python -m geoflight.campaign data/campaigns/generated_cities.yaml --out out/cities
name: generated_cities
scenario: ../generated_city.yaml
seeds:
  generate.seed: {first: 1, count: 100}
