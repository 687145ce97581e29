# The indicators and their event driver: MLE, MEGNO, OFLI, GALI, RQA, sections, an orbit's report.
atlas_core_folder()
