# Parameters of the map_annotations nodelet (rescue_mapping/MapAnnotations) at the station: operators' marks on the map.
file: ""                # YAML file of the annotations ("": memory only); station.launch passes one
map_frame: map          # the frame the annotations are kept in (an ADD in another frame is refused)
