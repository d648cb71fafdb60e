"""Monte Carlo debris footprints (NumPy): impact statistics, kernel-density probability grids
and containment contours, their regions as shapely polygons with bootstrap intervals on their
areas, their WGS84 geodetic features and RFC 7946 geodetic polygons (written as GeoJSON, KML by
`debrisjax.io`). The figure is `debrisjax.plotting.plot_footprint`."""

from ._contour_bootstrap import AreaInterval as AreaInterval
from ._contour_bootstrap import contour_area_intervals as contour_area_intervals
from ._density import Contour as Contour
from ._density import ImpactGrid as ImpactGrid
from ._density import containment_contours as containment_contours
from ._density import impact_grid as impact_grid
from ._geodetic import LaunchSite as LaunchSite
from ._geodetic import geodetic_features as geodetic_features
from ._geodetic import geodetic_to_local as geodetic_to_local
from ._geodetic import local_to_geodetic as local_to_geodetic
from ._geodetic import vincenty_direct as vincenty_direct
from ._geodetic_polygons import geodesic_area as geodesic_area
from ._geodetic_polygons import to_geodetic_geometry as to_geodetic_geometry
from ._regions import region_polygons as region_polygons
from ._regions import union_region as union_region
from ._statistics import Extents as Extents
from ._statistics import FootprintStatistics as FootprintStatistics
from ._statistics import SigmaEllipse as SigmaEllipse
from ._statistics import footprint_statistics as footprint_statistics
from ._statistics import gaussian_containment as gaussian_containment
from ._statistics import impact_points as impact_points
