# module spec: sources are added as the module is written
