<library path="lib/librescue_victim_nodelets">
  <class name="rescue_victim/EvidenceExtractor" type="rescue_victim::EvidenceExtractorNodelet" base_class_type="nodelet::Nodelet">
    <description>Skin, heat, motion and face evidence frames from a robot's colour and thermal cameras, placed on its scan.</description>
  </class>
  <class name="rescue_victim/VictimDetector" type="rescue_victim::VictimDetectorNodelet" base_class_type="nodelet::Nodelet">
    <description>The MRF victim detector: evidence frames to victim detections in the robot's odom frame, with crops and the last RFID tag.</description>
  </class>
  <class name="rescue_victim/VictimRegistry" type="rescue_victim::VictimRegistryNodelet" base_class_type="nodelet::Nodelet">
    <description>The station's victim registry: detections of all robots clustered into victims attached to the RFID graph, reviews, SQLite persistence.</description>
  </class>
</library>
