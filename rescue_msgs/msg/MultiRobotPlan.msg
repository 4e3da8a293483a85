# Joint plan of all robots (global task assignment plus multi-robot path planning, thesis 6.4).
Header header
SingleRobotPlan[] plans
float64 cost                # m, total path length of all plans
uint32 conflicts            # number of remaining vertex/edge conflicts between plans
