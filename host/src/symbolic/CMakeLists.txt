# module symbolic: sources are added as the module is written
