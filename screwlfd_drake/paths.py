"""Where the repository's own files live (models, bundled data, experiments)."""

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
REPO_DIR = PACKAGE_DIR.parent
MODELS_DIR = REPO_DIR / "models"
DATA_DIR = PACKAGE_DIR / "data"
EXPERIMENTS_DIR = REPO_DIR / "experiments"
DIAGRAMS_DIR = REPO_DIR / "diagrams"
