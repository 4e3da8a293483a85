# Parameters of the octomap_builder nodelet (rescue_mapping/OctomapBuilder).
resolution: 0.05      # m, OcTree leaf size
max_range: 4.0        # m, longer readings are not inserted
sweep_scans: 20       # scans per published sweep_cloud
marker_period: 2.0    # s between octomap_markers
save_period: 30.0     # s between .bt saves (and at shutdown)
bt_path: ""           # .bt file ("" : not saved)
base_frame: base_link
