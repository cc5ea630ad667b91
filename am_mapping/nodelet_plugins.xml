<library path="lib/libam_mapping_nodelets">
  <class name="am_mapping/MappingNodelet" type="am_mapping::MappingNodelet" base_class_type="nodelet::Nodelet">
    <description>Maintains the OctoMap, computes safe flight corridors on request, publishes map and corridor markers.</description>
  </class>
</library>
