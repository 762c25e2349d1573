# module solver: sources are added as the module is written
