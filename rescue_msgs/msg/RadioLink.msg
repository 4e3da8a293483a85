# State of one radio link between two agents (or an agent and the command post "station").
string a                    # agent name or "station"
string b
float32 signal_dbm          # dBm, received power (path loss and wall attenuation included)
float32 distance            # m
uint16 walls                # walls crossed by the straight line between the two
bool connected              # true if the link can carry data now
