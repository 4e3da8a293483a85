# Command of the monitoring agent to a robot (thesis 6.4.3).
uint8 GOTO_RFID = 0
uint8 STOP = 1
uint8 GLOBAL_PLAN_TERMINATION = 2
Header header
string robot
uint8 type
string target_uid           # tag to go to when type == GOTO_RFID
