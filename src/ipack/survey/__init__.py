"""Human packing-preference tables: the survey web app (extra ``ipack[survey]``), importers
for the BoxED dataset and merging, all in the format of BoxED's ``preferences_dev.csv``."""

from ipack.survey.boxed import import_boxed
from ipack.survey.tables import PairCounts, merge_tables, read_counts

__all__ = ["PairCounts", "import_boxed", "merge_tables", "read_counts"]
