<library path="lib/librescue_mapping_nodelets">
  <class name="rescue_mapping/ElevationMapper" type="rescue_mapping::ElevationMapperNodelet" base_class_type="nodelet::Nodelet">
    <description>Real-time elevation map from a tilted laser with the 3D pose tracker; patches anchored to RFID reads merged into a global elevation map with the station's corrected trajectory.</description>
  </class>
  <class name="rescue_mapping/LocalGrid" type="rescue_mapping::LocalGridNodelet" base_class_type="nodelet::Nodelet">
    <description>Local rolling log-odds occupancy grid (4 m at 40 mm) in the odometry frame, with a Gaussian-inflated planning copy.</description>
  </class>
  <class name="rescue_mapping/GlobalGrid" type="rescue_mapping::GlobalGridNodelet" base_class_type="nodelet::Nodelet">
    <description>Global occupancy grid at the station, rendered from the robots' scans along the RFID-SLAM corrected trajectories; map_server PGM/YAML output.</description>
  </class>
  <class name="rescue_mapping/OctomapBuilder" type="rescue_mapping::OctomapBuilderNodelet" base_class_type="nodelet::Nodelet">
    <description>Tilted-laser scans at the 3D pose into an OctoMap OcTree (sweeps as PointCloud2, occupied voxels as markers, .bt files).</description>
  </class>
  <class name="rescue_mapping/MapAnnotations" type="rescue_mapping::MapAnnotationsNodelet" base_class_type="nodelet::Nodelet">
    <description>The station's store of operators' map annotations (blocked, free, hazard polygons): edit_map service, latched map_annotations and markers, a YAML file.</description>
  </class>
</library>
