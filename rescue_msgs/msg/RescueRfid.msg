# GPX rescue extension: observed tags relative to the waypoint (RescueRFID_t). Integer fields: -1 = absent.
string[] ids                # ID elements as decimal strings (xsd:integer may exceed 64 bit)
int32 proximity             # m (RFIDProximity)
int32 bearing               # deg clockwise from true north, 0..359 (RFIDBearing)
int32 height                # m above ground (RFIDHeight)
