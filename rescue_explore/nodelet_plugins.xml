<library path="lib/librescue_explore_nodelets">
  <class name="rescue_explore/LocalExplorer" type="rescue_explore::LocalExplorerNodelet" base_class_type="nodelet::Nodelet">
    <description>A robot explores by itself: frontiers on its local grid, A* and path following, the visited-pose memory on RFID tags, tag deployment (thesis 6.2).</description>
  </class>
</library>
