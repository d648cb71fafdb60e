"""File formats: TOML scenarios with units, summary JSON and trajectory CSV."""

from ._batch import load_scenarios as load_scenarios
from ._batch import scenarios_from_dict as scenarios_from_dict
from ._batch import simulate_scenarios as simulate_scenarios
from ._config import Scenario as Scenario
from ._config import default_config_path as default_config_path
from ._config import load_scenario as load_scenario
from ._config import scenario_from_dict as scenario_from_dict
from ._dispersion import read_dispersion as read_dispersion
from ._errors import ConfigError as ConfigError
from ._files import csv_rows as csv_rows
from ._files import number_at as number_at
from ._files import read_text as read_text
from ._parameters import Case as Case
from ._parameters import build_case as build_case
from ._parameters import fixed_solver as fixed_solver
from ._parameters import parameters as parameters
from ._parameters import simulate_case as simulate_case
from ._units import parse_quantity as parse_quantity
from ._writers import file_stem as file_stem
from ._writers import summary_dict as summary_dict
from ._writers import write_batch_results as write_batch_results
from ._writers import write_summary_csv as write_summary_csv
from ._writers import write_summary_json as write_summary_json
from ._writers import write_trajectory_csv as write_trajectory_csv
