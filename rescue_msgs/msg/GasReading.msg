# CO2 concentration reading (a breathing victim raises it).
Header header
float32 ppm                 # parts per million
bool settled                # true once the sensor reading has stabilised
