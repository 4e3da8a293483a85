# Parameters of the command post's ingest server (rescue_command/command_post; rescue_command/server.py).
host: 127.0.0.1          # listen address: loopback unless the command post's network is set up for the wearables
port: 8470               # TCP port
max_body_bytes: 1048576  # B: larger batches get 413
rate_per_s: 2.0          # batches per second per device, sustained (over: 429 with Retry-After)
rate_burst: 20           # batches a device may send at once (its queue flushed after an outage)
max_speed: 3.0           # m/s: a fix implying more from the agent's previous one (on foot) is dropped and counted
mission_radius: 5000.0   # m around the scenario's geo_origin: fixes beyond are dropped, waypoints refuse the batch
parse_timeout: 5.0       # s to parse, validate and store one batch before 503
tls_cert: ""             # PEM certificate chain; with tls_key the server speaks HTTPS only
tls_key: ""              # PEM private key
map_frame: map           # the frame the fixes and reports are placed in (x east, y north at geo_origin)
edge_agents: []          # agents whose wearable's tag reads become RFID-SLAM edges (wearables outside ROS)
edge_k_distance: 0.05    # edge position std grows by this per m walked between two reads (PDR-like)
edge_sigma0: 0.10        # m, edge position std of a read itself
edge_sigma_theta: 0.5    # rad, edge heading std (a GPX fix has no heading: the reads' frames are the odom axes)
export_dir: ""           # at shutdown: mission.gpx, mission.geojson, global_grid.tif there ("": none)
# database, devices_file and team_file are set by the launch file.
review_service: /station/review_victim   # the victim registry's rescue_msgs/ReviewVictim (the status page's Confirm / Discard)
