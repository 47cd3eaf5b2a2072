# The check behind base.yaml's box height: the vacuum scene in a 60 mm box
# for 0.6 s, with snapshots every 0.005 s, to see how high the bed flies
# when the lid is far. Read the flight heights with
#   /usr/bin/python3 tools/flight_heights.py runs/vacuum_55Hz_G11_box_height
# Result and discussion: docs/validation.md, row 1 (box height).
extends: ../vacuum_55Hz_G11.yaml

simulation:
  end_time: 0.6 s
  output: runs/vacuum_55Hz_G11_box_height

components:
  box:
    hi: [8.25 mm, 0.65 mm, 60 mm]
  segregation: {type: segregation, every: 2404}  # 0.005 s
  series: {type: scalar_series, every: 2404}
  snapshots: {type: hdf5, every: 2404}
