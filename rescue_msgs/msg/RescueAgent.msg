# GPX rescue extension: the observing agent (RescueAgent_t).
string name                 # AgentName, empty if absent
string team                 # AgentTeam, empty if absent
