# Command-centre rescue order for a team (thesis 8.3).
Header header
string agent
uint32[] victim_ids         # in rescue order
float32 expected_survivors  # expected number of survivors of this sequence
