# test layers are added below
