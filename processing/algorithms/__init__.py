"""Processing algorithms; the provider loads every UavAlgorithm subclass defined in a module here."""
