# One entry of a tag's DRFID-SLAM memory (thesis 4.4, Algorithm 2).
uint8 MANAGED = 0           # an edge that ends at the tag that stores it; the tag's counter manages it
uint8 PROPAGATED = 1        # an edge carried along from other tags, kept with the counter it had at its managing tag
uint8 role                  # MANAGED or PROPAGATED
string managing_uid         # UID of the tag whose counter is authoritative for this edge
RfidEdge edge               # edge.counter is the managing tag's counter value when the edge was written
