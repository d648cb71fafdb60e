"""The file edge: TOML scenarios with units in, every file format out (summary JSON, trajectory
and summary CSV, GeoJSON/KML footprints, the Parquet store of Monte Carlo runs).
`ConfigError` is the one error of a config value that cannot be used."""

from .._config_error import ConfigError as ConfigError
from ._batch import load_scenarios as load_scenarios
from ._batch import scenarios_from_dict as scenarios_from_dict
from ._batch import simulate_scenarios as simulate_scenarios
from ._config import default_config_path as default_config_path
from ._config import load_scenario as load_scenario
from ._config import read_toml as read_toml
from ._config import scenario_from_dict as scenario_from_dict
from ._dispersion import parameter_dimension as parameter_dimension
from ._dispersion import read_dispersion as read_dispersion
from ._files import csv_rows as csv_rows
from ._files import number_at as number_at
from ._files import read_text as read_text
from ._footprint_run import run_footprint as run_footprint
from ._geodetic_formats import to_geojson as to_geojson
from ._geodetic_formats import to_kml as to_kml
from ._geodetic_formats import write_geojson as write_geojson
from ._geodetic_formats import write_kml as write_kml
from ._memory import check_fits as check_fits
from ._safety_config import load_safety_config as load_safety_config
from ._safety_config import safety_config_from_dict as safety_config_from_dict
from ._safety_report import safety_rows as safety_rows
from ._safety_report import write_safety_results as write_safety_results
from ._safety_tables import read_nominal_trajectory as read_nominal_trajectory
from ._safety_tables import read_population_strip as read_population_strip
from ._sample_store import CorruptChunkError as CorruptChunkError
from ._sample_store import SampleStore as SampleStore
from ._sample_store import read_manifest as read_manifest
from ._sample_store import read_samples as read_samples
from ._schema import flatten as flatten
from ._sized import output_times as output_times
from ._track_file import load_track as load_track
from ._units import PARSE_ERRORS as PARSE_ERRORS
from ._units import parse_quantity as parse_quantity
from ._units import registry as registry
from ._writers import atomic_write as atomic_write
from ._writers import file_stem as file_stem
from ._writers import summary_dict as summary_dict
from ._writers import writable_folder as writable_folder
from ._writers import write_batch_results as write_batch_results
from ._writers import write_json as write_json
from ._writers import write_summary_csv as write_summary_csv
from ._writers import write_summary_json as write_summary_json
from ._writers import write_trajectory_csv as write_trajectory_csv
