# Output of the slip classifier of slip_odometry (thesis 3.3).
Header header
bool slip                   # true when the decision tree classifies the current window as slippage
float32[4] wheel_speed_differences  # m/s: [v_LF - v_LR, v_RF - v_RR, v_LF - v_RF, v_LR - v_RR] (left, right, front, rear)
