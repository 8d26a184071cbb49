"""tb_dql's packages together: in-process runs (training, Fig. 4, Fig. 6, SLAM tours) and the analysis of runs."""
