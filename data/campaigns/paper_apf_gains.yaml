# The paper's offline APF study as a grid (Section VII-A, Table V): the attractive gain k_a
# (0.5 as flown, 3.8 of the run the paper reports as too aggressive), the repulsive gain k_r and
# the influence distance eta_0 around Table V's values, each combination flown through the
# Table VI world of gazebo_offline.yaml.
#   python -m geoflight.campaign data/campaigns/paper_apf_gains.yaml --out out/apf_gains
name: paper_apf_gains
scenario: ../gazebo_offline.yaml
grid:
  mission.apf.k_a: [0.5, 3.8]
  mission.apf.k_r: [0.35, 0.7]
  mission.apf.eta0_m: [1.5, 2.5]
