"""Learning layer: PCA, balanced SVM, active learning, KDE point choice, the per-device store.

Pure numpy / scipy / scikit-learn / sqlite3; knows nothing of robots or simulators.
"""
