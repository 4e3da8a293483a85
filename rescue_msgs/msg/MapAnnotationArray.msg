# Every operator annotation of the map (latched by the station's annotation store).
Header header               # frame: map
MapAnnotation[] annotations
