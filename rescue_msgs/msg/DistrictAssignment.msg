# Command-centre assignment of a team to districts (thesis 8.3).
Header header
string agent
uint32[] location_ids
