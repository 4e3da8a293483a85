# team_link (rescue_link/scripts/team_link): one per agent, on the agent's own ROS master.
broker_host: 127.0.0.1      # the MQTT broker (Mosquitto); on a real team, the command post's address
broker_port: 1883
keepalive: 5.0              # s, MQTT keep-alive: a dead link is noticed within 1.5 x this
resend_after: 5.0           # s without the receiver's acknowledgement before a message is sent again
max_message_bytes: 262144   # bytes, larger messages are refused (diagnostics count them), not sent
reconnect_min: 0.2          # s, first wait between connection attempts (doubling up to reconnect_max)
reconnect_max: 5.0          # s, longest wait between connection attempts
late_after: 2.0             # s of mission (ROS) time: a message applied later than this after it was produced
                            # counts as delivered late (held by an outage) in the delivery table
peers: [station]            # who this agent talks to; the command post lists its robots and responders
# outbox / inbox: SQLite files, default $ROS_HOME/rescue_link/<agent>_outbox.db and _inbox.db
