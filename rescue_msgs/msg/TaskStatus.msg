# A robot's report on its current task.
uint8 ACCOMPLISHED = 0
uint8 FAILURE = 1
Header header
string robot
uint8 type
string uid                  # tag of the task
string reason               # why it failed, empty otherwise
