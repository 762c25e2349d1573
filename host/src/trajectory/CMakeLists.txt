# trajectory CSV: implemented with obsctl simavr/simulate
