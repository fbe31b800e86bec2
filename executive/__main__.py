"""``python -m executive``: list the verbs."""
print("usage: python -m executive.<verb> --help   (verbs: tour, train, run, show, trace, docs)")
