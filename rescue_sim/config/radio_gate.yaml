# radio_gate (rescue_sim/scripts/radio_gate): the simulated radio opens and closes each agent's link to the broker.
agents: []                  # the agents whose team_link goes through a proxy here (agent i on first_port + i)
station: station            # the command post's name in /sim/radio
broker_host: 127.0.0.1      # the MQTT broker the proxies lead to
broker_port: 1883
first_port: 18840           # TCP port of the first agent's proxy
latency: 0.02               # s (wall clock), added to every chunk each way while a link is up
toxiproxy_server: ""        # path of toxiproxy-server ("": found on PATH; none: the built-in relay)
toxiproxy_port: 8474        # its HTTP API (loopback)
drain_timeout: 120.0        # s (wall) after the mission for the bridges' outboxes to empty before the run ends
radio_topic: /sim/radio     # the simulator's radio links (rescue_msgs/RadioLinks)
settle_topics: []           # after the outboxes empty, these topics must be quiet for settle_quiet before the end
settle_quiet: 10.0          # s (wall); longer than the station's graph publication lags its last edge
end_services: []            # std_srvs/Trigger services called (in order) once settled, e.g. [/station/global_grid/close_loops]
end_service_timeout: 120.0  # s (wall) each may take before the run ends without its answer
