# Parameters of the simulated wearable (rescue_command/wearable_feed): a responder's vest posting to the command post.
server: http://127.0.0.1:8470   # the command post's ingest server
fix_period: 1.0                 # s between track fixes (a phone's GPS / PDR rate)
batch_period: 5.0               # s of track per GPX batch
rearm_distance: 2.0             # m: a tag is reported again only after the responder was this far from its last report
# token, device, queue, team_file and reports are set by the launch file.
