<library path="lib/librescue_sim_nodelets">
  <class name="rescue_sim/Simulator" type="rescue_sim::SimulatorNodelet" base_class_type="nodelet::Nodelet">
    <description>Deterministic multi-agent disaster-area simulator: publishes each agent's lasers, IMU, wheel encoders,
      RFID detections and camera images on the real drivers' topics, ground truth under /sim, and /clock.</description>
  </class>
</library>
