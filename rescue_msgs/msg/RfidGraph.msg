# The joint RFID graph of all agents, before or after optimisation.
Header header               # frame_id: map
RfidNode[] nodes
RfidEdge[] edges
bool corrected              # true if the node poses are the result of an optimisation
float64 chi2                # weighted squared error of all edges at these node poses (dimensionless)
