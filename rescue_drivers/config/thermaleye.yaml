# Parameters of the thermaleye nodelet (rescue_drivers/ThermalEye): the ThermalEye 3600AS behind a frame grabber.
source: /dev/video0       # V4L2 device ("v4l2:/dev/v4l/by-id/..."), or for replay a video file ("file:run.avi")
                          # or an image sequence ("/data/run/frame_%04d.png")
calibration_file: ""      # camera_calibration_parsers YAML/INI; empty: nominal pinhole from the field of view
camera_name: thermaleye
frame_id: camera_thermal  # prefixed with the agent's namespace
grab_width: 0             # px asked of the grabber (0: its own; PAL grabbers give 720 x 576)
grab_height: 0
fps: 30.0                 # asked of the grabber
width: 160                # px, the sensor's resolution: every frame is brought to it
height: 120
min_spread: 2.0           # grey levels: a frame with a smaller standard deviation is "no signal" and dropped
replay_rate: 30.0         # Hz at which a file source is played
loop: true                # a file source starts again at its end
latency: 0.033            # s subtracted from the arrival time (analog signal and grabber: about one frame)
frame_timeout: 1.0        # s without a good frame before a device counts as gone and is reopened
hfov_deg: 50.0            # datasheet field of view, for the nominal model
vfov_deg: 37.0
reconnect_min: 0.5        # s, first back-off
reconnect_max: 8.0        # s
