<!-- plant_node as a nodelet (the other loop nodelets are ncs_compensation's). -->
<library path="lib/libncs_plant_nodelet">
  <class name="ncs_plant/PlantNodelet" type="ncs::PlantNodelet" base_class_type="nodelet::Nodelet">
    <description>plant_node as a nodelet (config/plant.yaml)</description>
  </class>
</library>
