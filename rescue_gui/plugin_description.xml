<library path="lib/librescue_gui_rviz">
  <class name="rescue_gui/RoboGui" type="rescue_gui::RoboGuiPanel" base_class_type="rviz::Panel">
    <description>RoboGui: one robot's camera with a head-up display, keyboard driving with a dead-man key, robot
      switching and an e-stop for every robot (thesis 2.5.3).</description>
  </class>
  <class name="rescue_gui/IncidentCommander" type="rescue_gui::IncidentCommanderPanel" base_class_type="rviz::Panel">
    <description>IncidentCommander: the team's state, high-level commands, and the victim registry's victims with
      their crops, confirmed or discarded (thesis 2.5.3).</description>
  </class>
  <class name="rescue_gui/AssignTarget" type="rescue_gui::TargetTool" base_class_type="rviz::Tool">
    <description>Click on the map to send the selected robot a target (HighLevelCommand GOTO_POSE in the map frame).</description>
  </class>
  <class name="rescue_gui/EditMap" type="rescue_gui::EditMapTool" base_class_type="rviz::Tool">
    <description>Drag on the map to mark an area blocked (left), free (Shift) or a hazard (Ctrl); right click removes one. The station keeps them; the robots' planners see them.</description>
  </class>
  <class name="rescue_gui/AlignMap" type="rescue_gui::AlignMapTool" base_class_type="rviz::Tool">
    <description>Drag to move the selected robot's map (Shift: turn it about the robot); the RFID-SLAM station re-anchors it and re-optimises.</description>
  </class>
</library>
