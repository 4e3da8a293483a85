# Rank order of robots for prioritised path planning.
Header header
string[] robots             # highest priority first
uint32 epoch                # increments with each new order
