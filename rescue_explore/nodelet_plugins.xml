<library path="lib/librescue_explore_nodelets">
  <class name="rescue_explore/LocalExplorer" type="rescue_explore::LocalExplorerNodelet" base_class_type="nodelet::Nodelet">
    <description>A robot explores by itself: frontiers on its local grid, A* and path following, the visited-pose memory on RFID tags, tag deployment (thesis 6.2).</description>
  </class>
  <class name="rescue_explore/TopoMap" type="rescue_explore::TopoMapNodelet" base_class_type="nodelet::Nodelet">
    <description>One robot's topological map: tags, its start and the edges between consecutive reads, merged with teammates' maps over the radio (thesis 6.3).</description>
  </class>
  <class name="rescue_explore/MonitoringAgent" type="rescue_explore::MonitoringAgentNodelet" base_class_type="nodelet::Nodelet">
    <description>The station's monitoring agent: sends robots stuck far from every frontier tag out with a conflict-free multi-robot plan, tag by tag (GotoRfid; thesis 6.4.3).</description>
  </class>
</library>
