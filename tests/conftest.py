

# --- executive: py_trees' blackboard is process-global; start every test with it empty ------
import pytest as _pytest_executive


@_pytest_executive.fixture(autouse=True)
def _clear_py_trees_blackboard():
    """Clear py_trees' global blackboard before and after each test."""
    import py_trees
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()
